"""BaseConfig: nested config classes that instantiate themselves recursively (legged_gym idiom)."""

import copy
import inspect


class BaseConfig:
    """A config class whose nested classes become member objects on construction."""

    def __init__(self) -> None:
        self.init_member_classes(self)

    @staticmethod
    def init_member_classes(obj) -> None:
        """Replace every nested class attribute of obj by an instance of it, recursively."""
        for key in dir(obj):
            if key == "__class__":
                continue
            var = getattr(obj, key)
            if isinstance(var, (list, dict)):
                # class-level lists/dicts would be shared by every instance: give each its own copy
                setattr(obj, key, copy.deepcopy(var))
            elif inspect.isclass(var):
                instance = var()
                setattr(obj, key, instance)
                BaseConfig.init_member_classes(instance)


def public_fields(obj) -> dict:
    """{name: value} of a config object's public non-callable fields, inherited ones included."""
    return {k: getattr(obj, k) for k in dir(obj) if not k.startswith("_") and not callable(getattr(obj, k))}
