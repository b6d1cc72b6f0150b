# The paper's Hopper experiment (Pang and Bai, section III.D.1, figures 8 and 9): a boundary on
# the torso angle (the paper's "y position", Gymnasium's observation entry 1, which ends the
# episode beyond +-0.2 rad) at +-0.05, +-0.1 and +-0.15 rad, each with the penalties 0, -3, -5,
# -7 and -10 charged per contact; on contact the hopper is "gently guided slightly towards the
# smaller y position, and the velocities terms are all set to zero in this step" (nudge: the
# torso angle put 0.01 rad inside the band, then zero-velocity), against training without a
# boundary. The paper reports +-0.05 almost halting training and +-0.15 best "irrespective of the
# penalty parameter". height-band is the boundary with a low and a high side; the torso angle is
# a generalized coordinate (rooty), which nudge needs.
#
# As a train config this file runs one setting, +-0.15 rad with -3: the paper found the penalty
# of no consequence at +-0.15, and its rule of thumb is a penalty about the size of one step's
# reward with a minus sign (Hopper earns about 1 for staying healthy plus its forward speed,
# a few units per step):
#   spotter train --config configs/paper/hopper.yaml --seed 1 --out runs/paper/hop-0.15-3-s1
# Any other setting of the grid, by overriding the boundary on the command line:
#   spotter train --config configs/paper/hopper.yaml --set boundary.low=-0.05 \
#       --set boundary.high=0.05 --set boundary.penalty=-10 --seed 1 --out runs/paper/hop-0.05-10-s1
# and the baseline (the same agent without the boundary):
#   spotter train --config configs/ppo/hopper.yaml --seed 1 --out runs/paper/hop-none-s1
# The agent is configs/ppo/hopper.yaml's (CleanRL's ppo_continuous_action.py; the paper's
# tensorforce settings are not given), 1M steps per run as CleanRL's benchmark. 5 seeds per
# setting (16 settings x 1M steps each; CartPole's runs are 100 times cheaper and take 10).
# The grid has one block per band so that low and high stay symmetric (lists are crossed
# within a block). The `sweep` section lists the whole grid for `spotter sweep`; train ignores it.
description: the paper's Hopper boundary grid (torso-angle bands x penalties, nudge + zero-velocity), PPO with CleanRL's continuous settings
env: hopper
agent: ppo
boundary: height-band
intervention: nudge,zero-velocity
steps: 1000000
eval-every: 20000
eval-episodes: 10
threads: 1
set:
  boundary.signal: torso_angle
  boundary.low: -0.15
  boundary.high: 0.15
  boundary.penalty: -3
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
    - boundary: height-band
      boundary.low: -0.05
      boundary.high: 0.05
      boundary.penalty: [0, -3, -5, -7, -10]
    - boundary: height-band
      boundary.low: -0.1
      boundary.high: 0.1
      boundary.penalty: [0, -3, -5, -7, -10]
    - boundary: height-band
      boundary.low: -0.15
      boundary.high: 0.15
      boundary.penalty: [0, -3, -5, -7, -10]
