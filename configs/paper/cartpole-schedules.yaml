# Schedules on CartPole (docs/reproduction.md, "What helps"): the paper's 10.8 degree ring with
# -7 and the push, static or changing during training, against no boundary. The harness comes off
# (boundary-off-when) once an unguarded evaluation reaches 200, 300 or 400; the ring widens from
# 8.4, 10.8 or 6 degrees to the failure angle (12) over 10,000 or 20,000 steps, or steps from 8.4
# to 10.8 at step 5,000; the penalty fades from -7 to 0 or from -12 to -3 over 20,000 steps.
# PPO with CleanRL's settings, as configs/paper/cartpole.yaml (whose grid this replaces).
#   spotter sweep configs/paper/cartpole-schedules.yaml --jobs 2 --out sweeps/cartpole-schedules
#   spotter report sweeps/cartpole-schedules --out reports/cartpole-schedules
description: schedules of CartPole's 10.8 degree ring (taken off, widened, penalty faded), PPO with CleanRL's defaults
env: cartpole
agent: ppo
boundary: ring-angle
intervention: push
steps: 100000
# Every 1,000 steps until an evaluation reaches the threshold, so that steps to threshold are
# timed to 1,000 steps (about 8% of a 12,500-step median); every 5,000 after, where a solved
# policy's long episodes would make fine evaluations cost more than the training.
eval-every: 1000
eval-every-solved: 5000
eval-episodes: 10
threads: 1
set:
  boundary.signal: pole_angle
  boundary.limit: 10.8
  boundary.penalty: -10
  agent.num_envs: 4
  agent.num_steps: 128
  agent.update_epochs: 4
  agent.num_minibatches: 4
  agent.learning_rate: 2.5e-4
  agent.anneal_lr: true
  agent.gamma: 0.99
  agent.gae_lambda: 0.95
  agent.clip_coef: 0.2
  agent.ent_coef: 0.01
  agent.vf_coef: 0.5
  agent.max_grad_norm: 0.5
sweep:
  seeds: 10
  threshold: 475
  grid:
    - boundary: none
    - boundary: ring-angle
      boundary.limit: 10.8
      boundary.penalty: -7
    - boundary: ring-angle
      boundary.penalty: -7
      boundary-off-when: ['eval>=200', 'eval>=300', 'eval>=400']
    - boundary: ring-angle
      boundary.penalty: -7
      schedule.boundary.limit: ['8.4@0,12@20000', '10.8@0,12@10000', '6@0,12@20000', 'step:8.4@0,10.8@5000']
    - boundary: ring-angle
      boundary.limit: 10.8
      schedule.boundary.penalty: ['-7@0,0@20000', '-12@0,-3@20000']
