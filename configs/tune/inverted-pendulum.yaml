# A tune of InvertedPendulum's ring (docs/sweeps.md, "Tune"), based on
# configs/paper/inverted-pendulum.yaml: PPO with CleanRL's continuous settings, 200,000 steps,
# threshold 950. The pole fails at 0.2 rad (11.46 degrees); the paper grid's rings are at 50%,
# 70% and 90% of that.
#   spotter tune configs/tune/inverted-pendulum.yaml --jobs 2 --out tunes/inverted-pendulum
#
# Run on the project's AMD EPYC (quiet, --jobs 2): 123 runs in 523 s. The pick, the 10.31 degree
# ring with penalty 0, reached 950 in a median 18,750 steps on the 20 held-out seeds against
# 20,000 without boundary: ratio 0.94 [0.75, 1.14], no clear difference; it falls less on the
# way (660 [636, 680] terminated episodes against 734 [710, 786];
# docs/reproduction/tune-inverted-pendulum.md).
#
# Budget, estimated before the run: the paper grid's 200,000-step runs took about 8 s each (190
# runs in 13 min with --jobs 2, docs/reproduction.md). The stages:
#   rung 1: 14 settings + baseline x 2 seeds x  50,000 steps = 30 runs,  1.5 M steps
#   rung 2:  5 settings + baseline x 3 seeds x 100,000 steps = 18 runs,  1.8 M steps
#   rung 3:  2 settings + baseline x 5 seeds x 200,000 steps = 15 runs,  3.0 M steps
#   held-out: 2 finalists + baseline x 20 seeds x 200,000   = 60 runs, 12.0 M steps
# 18.3 M steps, about 90 full-length runs: some 6 min with --jobs 2 on a quiet machine, 15 min
# loaded. 50,000 steps is the shortest rung that still separates settings: the baseline reaches
# 950 at around 40,000 to 60,000 steps in the paper sweep, so a shorter rung would rank settings
# by noise before the threshold.
description: tune InvertedPendulum's ring (placement, penalty, intervention, schedule), PPO with CleanRL's continuous settings
env: inverted-pendulum
agent: ppo
boundary: ring-angle
intervention: push
steps: 200000
eval-every: 2500
eval-episodes: 10
checkpoint-every: 50000
threads: 1
set:
  boundary.signal: pole_angle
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
  threshold: 950
  grid:
    - boundary: none
    - boundary: ring-angle
      intervention: push
      boundary.limit: [5.73, 8.02, 10.31]
      boundary.penalty: [0, -5, -10]
    - boundary: ring-angle
      intervention: nudge
      boundary.limit: [8.02, 10.31]
      boundary.penalty: -5
    # The tight ring loosened to the failure angle by 100,000 steps; the 8.02 degree ring taken
    # off (moved to 11.46) at 50,000 steps. A rung shorter than a schedule sees only its start.
    - boundary: ring-angle
      intervention: push
      boundary.penalty: -5
      schedule.boundary.limit: ['5.73@0,11.46@100000', 'step:8.02@0,11.46@50000']
    - boundary: ring-angle
      intervention: push
      boundary.limit: 8.02
      boundary.penalty: -5
      boundary-off-when: eval>=900
tune:
  objective: steps
  unreached_factor: 2
  search_seeds: 5
  heldout_seeds: 101..120
  finalists: 2
  rungs:
    - {steps: 50000, seeds: 2, keep: 1/3}
    - {steps: 100000, seeds: 3, keep: 1/3}
    - {steps: 200000, seeds: 5}
