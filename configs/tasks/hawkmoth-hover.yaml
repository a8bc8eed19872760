# flapgym task hawkmoth-hover: Hawkmoth hover (paper Table 3).
# A copy of flapgym/data/tasks/hawkmoth-hover.yaml (tests/model/test_task.py keeps them equal).
# A copy with other values is a custom task: gymnasium.make("flapgym/MonarchHover-v0", task="path/to/task.yaml").
name: hawkmoth-hover
insect: hawkmoth
gait: hawkmoth-hover
gait_fixed_abdomen: hawkmoth-hover
x_f:
- 0.0
- 0.0
- 0.0
J_ref: 0.1282
J_ref_fixed_abdomen: 0.1282
max_episode_steps: 100
description: Hawkmoth hover (paper Table 3).
