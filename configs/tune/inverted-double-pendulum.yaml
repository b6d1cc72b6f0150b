# A tune of InvertedDoublePendulum's joint-flex boundary (docs/sweeps.md, "Tune"), based on
# configs/paper/inverted-double-pendulum.yaml: PPO with CleanRL's continuous settings, threshold
# 9100 (the env's own). The paper grid ran 1,000,000 steps, but every setting reached 9100 at
# about 100,000 steps (docs/reproduction.md): the full budget here is 300,000 steps, three times
# that, which keeps the slow settings' misses visible and costs a third.
#   spotter tune configs/tune/inverted-double-pendulum.yaml --jobs 2 --out tunes/inverted-double-pendulum
#
# Budget, estimated before the run: the paper grid's 1,000,000-step runs took about 37 s each
# (37 runs in 11 min with --jobs 2), so about 11 s per 300,000 steps. The stages:
#   rung 1: 11 settings + baseline x 2 seeds x  75,000 steps = 24 runs,  1.8 M steps
#   rung 2:  4 settings + baseline x 3 seeds x 150,000 steps = 15 runs,  2.25 M steps
#   rung 3:  2 settings + baseline x 5 seeds x 300,000 steps = 15 runs,  4.5 M steps
#   held-out: 2 finalists + baseline x 20 seeds x 300,000   = 60 runs, 18.0 M steps
# 26.5 M steps: some 10 min with --jobs 2 quiet, 25 min loaded. Rung 1's 75,000 steps is just
# under the baseline's 100,000 to threshold: there a setting that helps shows as a hit, and the
# others are ranked by their mean evaluation return (the tie-break), so rung 1 keeps a third.
#
# Run on the project's AMD EPYC (quiet, --jobs 2): 114 runs, of which the 62 that an earlier
# attempt (before ties had a tie-break; 114 runs in 11 min 43 s) had not run took 7 min 34 s.
# No setting reached 9100 in rung 1. The pick, the 0.4 rad band widened to 1 rad over 100,000
# steps with -3, reached 9100 in a median 92,500 steps on the 20 held-out seeds against 95,000
# without boundary: ratio 0.97 [0.88, 1.12], no clear difference
# (docs/reproduction/tune-inverted-double-pendulum.md).
description: tune InvertedDoublePendulum's joint-flex boundary (limit, penalty, schedule), PPO with CleanRL's continuous settings
env: inverted-double-pendulum
agent: ppo
boundary: joint-flex
intervention: push
steps: 300000
eval-every: 5000
eval-episodes: 10
checkpoint-every: 50000
threads: 1
set:
  boundary.signal: hinge2_angle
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
  threshold: 9100
  grid:
    - boundary: none
    - boundary: joint-flex
      boundary.limit: [0.4, 0.5, 0.6]
      boundary.penalty: [0, -3, -7]
    # A tight limit loosened over the first 100,000 steps.
    - boundary: joint-flex
      boundary.penalty: -3
      schedule.boundary.limit: ['0.4@0,1.0@100000']
    - boundary: joint-flex
      boundary.limit: 0.5
      boundary.penalty: -3
      boundary-off-when: eval>=8000
tune:
  objective: steps
  unreached_factor: 2
  search_seeds: 5
  heldout_seeds: 101..120
  finalists: 2
  rungs:
    - {steps: 75000, seeds: 2, keep: 1/3}
    - {steps: 150000, seeds: 3, keep: 1/2}
    - {steps: 300000, seeds: 5}
