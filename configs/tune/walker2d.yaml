# A tune of Walker2d's torso-pitch band (docs/sweeps.md, "Tune"), based on
# configs/paper/walker2d.yaml: PPO with CleanRL's continuous settings, 1,000,000 steps, threshold
# 3000 (the env's own). The floors of the paper grid all hindered, so the search is over pitch
# bands and a schedule that takes the band off: the paper grid's tight band with -7 led the
# baseline to about 140,000 steps, then fell behind (docs/reproduction.md).
#   spotter tune configs/tune/walker2d.yaml --jobs 2 --out tunes/walker2d
#
# Budget, estimated before the run: a 1,000,000-step Walker2d run takes 55 to 67 s. The stages:
#   rung 1: 8 settings + baseline x 2 seeds x   250,000 steps = 18 runs,  4.5 M steps
#   rung 2: 3 settings + baseline x 3 seeds x   500,000 steps = 12 runs,  6 M steps
#   rung 3: 2 settings + baseline x 3 seeds x 1,000,000 steps =  9 runs,  9 M steps
#   held-out: 2 finalists + baseline x 10 seeds x 1,000,000  = 30 runs, 30 M steps
# about 50 M steps: 30 min with --jobs 2 quiet, an hour loaded; 10 held-out seeds, not 20, to fit
# the 8-hour plan. Objective auc for the search (few runs reach 3000 by 250,000 steps).
#
# Run on the project's AMD EPYC (quiet, --jobs 2): 69 runs in 21 min 34 s. The pick, the +-0.25
# band widened to +-1.5 rad over 300,000 steps with -7: ratio 1.06 [0.62, 1.50] on the 10
# held-out seeds, no clear difference; the same band dropped at 140,000 steps 0.62 [0.37, 1.15].
# Both fall far less on the way (1,120 and 513 terminated episodes before 3000 against 2,056;
# docs/reproduction/tune-walker2d.md).
description: tune Walker2d's torso-pitch band (width, penalty, schedule), PPO with CleanRL's continuous settings
env: walker2d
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
  threshold: 3000
  grid:
    - boundary: none
    - boundary: height-band
      boundary.low: -0.25
      boundary.high: 0.25
      boundary.penalty: [0, -3, -7]
    - boundary: height-band
      boundary.low: -0.5
      boundary.high: 0.5
      boundary.penalty: [0, -3, -7]
    # The tight band with -7 taken off (widened past the 1 rad failure pitch) at 140,000 steps,
    # where it stopped leading in the paper grid; or widened gradually by 300,000.
    - boundary: height-band
      boundary.penalty: -7
      schedule.boundary.low: 'step:-0.25@0,-1.5@140000'
      schedule.boundary.high: 'step:0.25@0,1.5@140000'
    - boundary: height-band
      boundary.penalty: -7
      schedule.boundary.low: '-0.25@0,-1.5@300000'
      schedule.boundary.high: '0.25@0,1.5@300000'
tune:
  objective: auc
  threshold: 3000
  search_seeds: 3
  heldout_seeds: 101..110
  finalists: 2
  rungs:
    - {steps: 250000, seeds: 2, keep: 1/3}
    - {steps: 500000, seeds: 3, keep: 2}
    - {steps: 1000000, seeds: 3}
