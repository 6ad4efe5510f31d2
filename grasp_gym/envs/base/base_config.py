"""BaseConfig: nested config classes that instantiate themselves recursively (legged_gym idiom)."""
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
            if inspect.isclass(var):
                instance = var()
                setattr(obj, key, instance)
                BaseConfig.init_member_classes(instance)
