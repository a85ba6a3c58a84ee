"""Exceptions raised for bad input; each maps to exit code 2 in the CLI.

Every message is meant for the person who wrote the file, so it starts with the file (and line,
where known) and names the field at fault.
"""


class BtVlaError(Exception):
    """Base of every error that is the user's input, not a bug in bt_vla."""


class SceneError(BtVlaError):
    """A scene file is missing, unreadable or breaks the scene contract."""


class RulesError(BtVlaError):
    """A rule-base file is malformed."""


class RobotConfigError(BtVlaError):
    """A robot config cannot be found or does not match its model."""


class TreeLoadError(BtVlaError):
    """A behaviour-tree file is refused before any tick.

    Carries all problems found in the file, each already formatted as ``file:line: message``.
    """

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class IKMemoryError(BtVlaError):
    """A saved IK warm-start memory cannot be read or belongs to another robot."""


class ReplayError(BtVlaError):
    """A record cannot be replayed: it is not a decision record, or its plan breaks a limit."""


class InstructionError(BtVlaError):
    """An instruction that cannot be used at all (for example, empty)."""


class PlaybackError(BtVlaError):
    """A plan cannot be shown: the record does not fit the robot or scene, or the viewer cannot start."""
