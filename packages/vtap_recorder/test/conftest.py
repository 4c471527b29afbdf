"""rclpy's first type-support lookup imports rosidl_generator_py -> lark -> the deprecated sre_parse: under
-W error that DeprecationWarning would fail the first test that serialises a message. Import it once, quietly
(the same workaround as tests/conftest.py)."""
import warnings

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", message="module 'sre_.*' is deprecated", category=DeprecationWarning)
    import rosidl_generator_py  # noqa: F401
