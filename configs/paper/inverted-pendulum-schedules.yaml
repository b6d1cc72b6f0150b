# Schedules on InvertedPendulum (docs/reproduction.md, "What helps"): the grid's best static ring
# (10.31 degrees, penalty 0, the pole pushed back; the pole fails at 11.46 degrees, 0.2 rad)
# static or changing during training, against no boundary. The harness comes off
# (boundary-off-when) once an unguarded evaluation reaches 500, 700 or 900; the ring widens to
# the failure angle from 10.31 or 8.02 degrees over 50,000 steps or from 5.73 over 100,000, or
# steps from 8.02 to 10.31 at step 25,000; a penalty of -5 fades to 0 over 50,000 steps.
# PPO with CleanRL's continuous settings, as configs/paper/inverted-pendulum.yaml (whose grid this
# replaces).
#   spotter sweep configs/paper/inverted-pendulum-schedules.yaml --jobs 2 --out sweeps/ip-schedules
#   spotter report sweeps/ip-schedules --out reports/ip-schedules
description: schedules of InvertedPendulum's 10.31 degree ring (taken off, widened, penalty faded), PPO with CleanRL's continuous settings
env: inverted-pendulum
agent: ppo
boundary: ring-angle
intervention: push
steps: 200000
# Every 1,000 steps until an evaluation reaches the threshold, so that steps to threshold are
# timed to 1,000 steps (about 8% of a 12,500-step median); every 5,000 after, where a solved
# policy's long episodes would make fine evaluations cost more than the training.
eval-every: 1000
eval-every-solved: 5000
eval-episodes: 10
threads: 1
set:
  boundary.signal: pole_angle
  boundary.limit: 10.31
  boundary.penalty: -10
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
  seeds: 10
  threshold: 950
  grid:
    - boundary: none
    - boundary: ring-angle
      boundary.limit: 10.31
      boundary.penalty: 0
    - boundary: ring-angle
      boundary.limit: 10.31
      boundary.penalty: 0
      boundary-off-when: ['eval>=500', 'eval>=700', 'eval>=900']
    - boundary: ring-angle
      boundary.penalty: 0
      schedule.boundary.limit: ['10.31@0,11.46@50000', '8.02@0,11.46@50000', '5.73@0,11.46@100000', 'step:8.02@0,10.31@25000']
    - boundary: ring-angle
      boundary.limit: 10.31
      schedule.boundary.penalty: ['-5@0,0@50000']
