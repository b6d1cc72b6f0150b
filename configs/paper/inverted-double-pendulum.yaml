# The paper's InvertedDoublePendulum experiment (Pang and Bai, section III.D, figures 6 and 7): a
# boundary at the height of the joint between the two poles that lets that joint flex 0.4, 0.5
# or 0.6 rad, each with the penalties 0, -3, -4, -5, -6 and -7 charged per contact (the paper
# lists the six values; "-3 ... -7" is every integer from -3 to -7), and on contact "an action of
# -1 or 1 ... depending on the sign of the angles" (push: the env's restoring action at full
# scale), against training without a boundary. The paper reports 0.4 rad hindering learning, 0.5
# rad with -7 accelerating it most, and 0.6 rad accelerating it less.
#
# As a train config this file runs one setting, the paper's best, 0.5 rad with -7:
#   spotter train --config configs/paper/inverted-double-pendulum.yaml --seed 1 \
#       --out runs/paper/idp-0.5-7-s1
# Any other setting of the grid, by overriding the boundary on the command line:
#   spotter train --config configs/paper/inverted-double-pendulum.yaml --set boundary.limit=0.4 \
#       --set boundary.penalty=-3 --seed 1 --out runs/paper/idp-0.4-3-s1
# and the baseline (the same agent without the boundary):
#   spotter train --config configs/ppo/inverted-double-pendulum.yaml --steps 1000000 --seed 1 \
#       --out runs/paper/idp-none-s1
# The agent is configs/ppo/inverted-double-pendulum.yaml's (CleanRL's ppo_continuous_action.py;
# the paper's tensorforce settings are not given). 1M steps per run, CleanRL's MuJoCo budget
# (its reference return for this env is at 8M): the grid measures how much sooner a boundary
# gets there. 5 seeds per setting (19 settings x 1M steps each; CartPole's runs are 100 times
# cheaper and take 10). The `sweep` section lists the whole grid for `spotter sweep`; train ignores
# it.
description: the paper's InvertedDoublePendulum boundary grid (joint flex x penalties, push), PPO with CleanRL's continuous settings
env: inverted-double-pendulum
agent: ppo
boundary: joint-flex
intervention: push
steps: 1000000
eval-every: 20000
eval-episodes: 10
threads: 1
set:
  boundary.signal: hinge2_angle
  boundary.limit: 0.5
  boundary.penalty: -7
  agent.num_envs: 1
  agent.num_steps: 2048
  agent.update_epochs: 10
  agent.num_minibatches: 32
  agent.learning_rate: 3.0e-4
  agent.anneal_lr: true
  agent.gamma: 0.99
  agent.gae_lambda: 0.95
  agent.clip_coef: 0.2
  agent.clip_vloss: true
  agent.ent_coef: 0.0
  agent.vf_coef: 0.5
  agent.max_grad_norm: 0.5
  agent.target_kl: 0
  agent.norm_adv: true
  agent.norm_obs: true
  agent.norm_reward: true
  agent.hidden_sizes: "64,64"
  agent.activation: tanh
  agent.init_log_std: 0.0
  agent.backend: eigen
sweep:
  seeds: 5
  grid:
    - boundary: none
    - boundary: joint-flex
      boundary.limit: [0.4, 0.5, 0.6]
      boundary.penalty: [0, -3, -4, -5, -6, -7]
