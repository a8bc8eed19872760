# flapgym task fruitfly-hover: Fruit fly hover (paper Table 3).
# A copy of flapgym/data/tasks/fruitfly-hover.yaml (tests/model/test_task.py keeps them equal).
# A copy with other values is a custom task: gymnasium.make("flapgym/MonarchHover-v0", task="path/to/task.yaml").
name: fruitfly-hover
insect: fruitfly
gait: fruitfly-hover
gait_fixed_abdomen: fruitfly-hover
x_f:
- 0.0
- 0.0
- 0.0
J_ref: 1.018e-06
J_ref_fixed_abdomen: 1.018e-06
max_episode_steps: 100
description: Fruit fly hover (paper Table 3).
