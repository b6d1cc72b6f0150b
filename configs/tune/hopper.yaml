# A tune of Hopper's torso-angle band (docs/sweeps.md, "Tune"), based on configs/paper/hopper.yaml:
# PPO with CleanRL's continuous settings, 1,000,000 steps, threshold 2500 (docs/reproduction.md's;
# the env's own 3800 is out of reach in a million steps).
#   spotter tune configs/tune/hopper.yaml --jobs 2 --out tunes/hopper
#
# Budget, estimated before the run: a 1,000,000-step Hopper run takes about 70 s (25 runs in 15 min
# with --jobs 2, docs/reproduction.md). Hopper is the expensive task, so the search is small and
# the held-out stage has 10 seeds, not 20 (where the 8-hour plan cuts):
#   rung 1: 8 settings + baseline x 2 seeds x   250,000 steps = 18 runs,  4.5 M steps
#   rung 2: 3 settings + baseline x 3 seeds x   500,000 steps = 12 runs,  6 M steps
#   rung 3: 2 settings + baseline x 3 seeds x 1,000,000 steps =  9 runs,  9 M steps
#   held-out: 2 finalists + baseline x 10 seeds x 1,000,000  = 30 runs, 30 M steps
# 49.5 M steps, about 50 full runs: about 30 min with --jobs 2 quiet, an hour loaded. 250,000
# steps is where the paper grid's runs first reach 2500, so objective auc (the mean evaluation
# return), which ranks runs that have not reached the threshold yet, is used for the search; the
# held-out verdict is on steps to 2500 all the same.
#
# Run on the project's AMD EPYC (quiet, --jobs 2): 69 runs in 14 min 54 s. The pick, the +-0.15
# band widened to +-1 rad over 500,000 steps with -3, reached 2500 in a median 155,000 steps on
# the 10 held-out seeds against 195,000 without boundary: ratio 0.79 [0.45, 1.14], no clear
# difference, with about half the falls on the way (699 [588, 939] terminated episodes against
# 1,310 [1,082, 1,682]; docs/reproduction/tune-hopper.md). The +-0.3 bands below lie outside
# Hopper's healthy_angle_range (+-0.2 rad): the episode ends before they are touched, so their
# runs are the baseline's, byte for byte. They stay, as run.
description: tune Hopper's torso-angle band (width, penalty, schedule), PPO with CleanRL's continuous settings
env: hopper
agent: ppo
boundary: height-band
intervention: nudge,zero-velocity
steps: 1000000
eval-every: 10000
eval-episodes: 10
checkpoint-every: 100000
threads: 1
set:
  boundary.signal: torso_angle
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
  threshold: 2500
  grid:
    - boundary: none
    - boundary: height-band
      boundary.low: -0.15
      boundary.high: 0.15
      boundary.penalty: [0, -3, -10]
    - boundary: height-band
      boundary.low: -0.3
      boundary.high: 0.3
      boundary.penalty: [0, -3, -10]
    # The +-0.15 band widened to +-1 rad (off, in effect) by 500,000 steps, or dropped at 300,000.
    - boundary: height-band
      boundary.penalty: -3
      schedule.boundary.low: '-0.15@0,-1@500000'
      schedule.boundary.high: '0.15@0,1@500000'
    - boundary: height-band
      boundary.penalty: -3
      schedule.boundary.low: 'step:-0.15@0,-1@300000'
      schedule.boundary.high: 'step:0.15@0,1@300000'
tune:
  objective: auc
  threshold: 2500
  search_seeds: 3
  heldout_seeds: 101..110
  finalists: 2
  rungs:
    - {steps: 250000, seeds: 2, keep: 1/3}
    - {steps: 500000, seeds: 3, keep: 2}
    - {steps: 1000000, seeds: 3}
