# flapgym task monarch-hover: Monarch hover (paper Table 1): stay at the start position.
# A copy of flapgym/data/tasks/monarch-hover.yaml (tests/model/test_task.py keeps them equal).
# A copy with other values is a custom task: gymnasium.make("flapgym/MonarchHover-v0", task="path/to/task.yaml").
name: monarch-hover
insect: monarch
gait: monarch-hover
gait_fixed_abdomen: monarch-hover-fixed-abdomen
x_f:
- 0.0
- 0.0
- 0.0
J_ref: 0.0298
J_ref_fixed_abdomen: 0.0313
max_episode_steps: 100
description: 'Monarch hover (paper Table 1): stay at the start position.'
