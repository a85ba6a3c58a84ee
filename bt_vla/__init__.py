"""bt_vla: instruction + perceived scene -> act, ask or refuse, run as a safety-guarded behaviour tree."""

from bt_vla.engine import Engine, decide
from bt_vla.errors import BtVlaError, RobotConfigError, RulesError, SceneError, TreeLoadError
from bt_vla.record import DecisionRecord

__version__ = "0.1.0"

__all__ = [
    "BtVlaError",
    "DecisionRecord",
    "Engine",
    "RobotConfigError",
    "RulesError",
    "SceneError",
    "TreeLoadError",
    "__version__",
    "decide",
]
