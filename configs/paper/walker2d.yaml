# A Walker2d experiment after the paper's (Pang and Bai, section III.D.2, figures 10 and 11: the
# section has the figures only, no values). Walker2d-v5 ends an episode when the torso height
# (rootz, qpos[1]) leaves (0.8, 2.0) m or the torso angle leaves (-1, 1) rad; it stands at
# 1.25 m. The boundary here is a floor under the torso: height-band on torso_height with the low
# side at 0.85, 0.9 and 0.95 m and the high side open, each with the Hopper penalties 0, -3, -5,
# -7 and -10 per contact, and the Hopper intervention (nudge: the torso put 0.01 m above the low
# side, then zero-velocity), against training without a boundary.
#
# Why these heights. Standing at 1.25 m, the torso has 0.45 m to fall before the episode ends. In
# the paper the best boundaries sat close to failure (CartPole's 10.8 of 12 degrees, 90% of the
# way; Hopper's 0.15 of 0.2 rad, 75%) and the tight ones (Hopper 0.05 rad, 25%; CartPole 6 degrees,
# 50%) hindered learning. 0.95, 0.9 and 0.85 m are 67%, 78% and 89% of the way down, the range
# where the paper's boundaries helped. Measured on this port: a passive walker (`spotter rollout
# --env walker2d --agent constant`) sinks through 0.9 m about 5 steps before it ends at 0.8 m, so
# every floor here catches a collapse; three walkers trained without a boundary
# (configs/ppo/walker2d.yaml, 1M steps, seeds 1-3, 3.9-4.9 m/s) dip below 0.95 m on 1.6-2.6% of
# their steps, below 0.9 m on 0-1.7% and below 0.85 m on 0-0.3%, so 0.85 m guards falls only, while
# 0.95 m also touches the low point of fast strides (the grid spans both). A floor above about 1.05
# m (less than half the way) would catch ordinary strides on 5% of the steps or more and, by the
# paper's results, restrict the agent. Early episodes of this env mostly end by the torso pitching
# past -1 rad at 1.0-1.17 m (random actions), which no height floor touches: the boundary helps
# once the agent stops tipping over and starts falling down.
# The high side stays open: leaving through 2.0 m (a jump) is not the failure being guarded.
# The floors all hindered (docs/reproduction.md), so the grid also holds the other natural
# boundary, the one that guards those early pitch failures: a band on torso_angle at +-0.25, +-0.5
# and +-0.75 rad (Hopper's 25%, 50% and 75% of the way to failure), with the same penalties and
# intervention (the torso's pitch put 0.01 rad inside the band, then zero-velocity):
#   spotter train --config configs/paper/walker2d.yaml --set boundary.signal=torso_angle \
#       --set boundary.low=-0.5 --set boundary.high=0.5 --seed 1 --out runs/paper/walk-pitch-0.5
#
# As a train config this file runs one setting, 0.9 m with -3 (the middle height, about Hopper's
# best fraction of the way to failure, and a penalty of about one step's reward with a minus
# sign, the paper's rule of thumb):
#   spotter train --config configs/paper/walker2d.yaml --seed 1 --out runs/paper/walk-0.9-3-s1
# Any other setting of the grid, by overriding the boundary on the command line:
#   spotter train --config configs/paper/walker2d.yaml --set boundary.low=0.85 \
#       --set boundary.penalty=-7 --seed 1 --out runs/paper/walk-0.85-7-s1
# and the baseline (the same agent without the boundary):
#   spotter train --config configs/ppo/walker2d.yaml --seed 1 --out runs/paper/walk-none-s1
# The agent is configs/ppo/walker2d.yaml's (CleanRL's ppo_continuous_action.py), 1M steps per
# run as CleanRL's benchmark, 5 seeds per setting (31 settings: the baseline, 15 floors, 15
# torso-pitch bands). The `sweep` section lists the whole grid for `spotter sweep`; train ignores
# it.
description: a Walker2d boundary grid after the paper's (torso-height floors and torso-pitch bands x penalties, nudge + zero-velocity), PPO with CleanRL's continuous settings
env: walker2d
agent: ppo
boundary: height-band
intervention: nudge,zero-velocity
steps: 1000000
eval-every: 20000
eval-episodes: 10
threads: 1
set:
  boundary.signal: torso_height
  boundary.low: 0.9
  boundary.high: inf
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
      boundary.low: [0.85, 0.9, 0.95]
      boundary.high: inf
      boundary.penalty: [0, -3, -5, -7, -10]
    # The torso-pitch bands (added after the floors, which all hindered: docs/reproduction.md):
    # height-band on torso_angle at +-0.25, +-0.5 and +-0.75 rad, Hopper's 25%, 50% and 75% of the
    # way to failure (the episode ends past +-1 rad), the same penalties and intervention.
    - boundary: height-band
      boundary.signal: torso_angle
      boundary.low: -0.25
      boundary.high: 0.25
      boundary.penalty: [0, -3, -5, -7, -10]
    - boundary: height-band
      boundary.signal: torso_angle
      boundary.low: -0.5
      boundary.high: 0.5
      boundary.penalty: [0, -3, -5, -7, -10]
    - boundary: height-band
      boundary.signal: torso_angle
      boundary.low: -0.75
      boundary.high: 0.75
      boundary.penalty: [0, -3, -5, -7, -10]
