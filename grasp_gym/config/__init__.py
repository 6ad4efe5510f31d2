"""Config machinery: nested config classes, field reflection, --set overrides and number checks (pure Python)."""

from grasp_gym.config.base_config import BaseConfig, public_fields
from grasp_gym.config.checks import check_numbers
from grasp_gym.config.fields import class_to_dict, fresh_copy, to_plain, update_class_from_dict
from grasp_gym.config.overrides import apply_overrides, split_override

__all__ = [
    "BaseConfig",
    "apply_overrides",
    "check_numbers",
    "class_to_dict",
    "fresh_copy",
    "public_fields",
    "split_override",
    "to_plain",
    "update_class_from_dict",
]
