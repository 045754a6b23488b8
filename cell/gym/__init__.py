"""The cell's decisions as a Gymnasium environment, `workcell/WorkCell-v0` (cell.gym.env).

`import cell` registers it; `gymnasium.make("workcell/WorkCell-v0", scenario=...)` builds it,
`gymnasium.make_vec` vectorises it. `SequencerPolicy` is the built-in sequencer as a policy,
`MaskedRandomPolicy` a random one that respects the mask, `run_episode` runs one.
"""

from cell.gym.env import WorkCellEnv
from cell.gym.policy import MaskedRandomPolicy, SequencerPolicy, run_episode
from cell.registration import ENV_ID, register

__all__ = ["ENV_ID", "MaskedRandomPolicy", "SequencerPolicy", "WorkCellEnv", "register",
           "run_episode"]
