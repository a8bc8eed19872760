# flapgym task (shipped data; configs/tasks/fruitfly-hover.yaml is the user-facing copy, tests/model/test_task.py keeps them equal)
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
