# flapgym task (shipped data; configs/tasks/hawkmoth-hover.yaml is the user-facing copy, tests/model/test_task.py keeps them equal)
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
