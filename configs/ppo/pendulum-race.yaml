# PPO on Pendulum-v1 with the settings of RLtools' PPO pendulum benchmark (Eschmann et al.,
# "RLtools: A Fast, Portable Deep Reinforcement Learning Library for Continuous Control", the
# PPO Pendulum-v1 row: 0.62 s of wall time on one core, return -172 +- 114), so that Spotter's
# time can be compared with it (bench/pendulum_race.sh runs it for five seeds).
#
# Where each setting comes from (the values as issue 8 states the benchmark; the PPO pendulum
# config of RLtools' zoo, rl/zoo/ppo/pendulum_v1, has GAMMA 0.95 and 74 loop steps instead):
#   num_envs 4, num_steps 1024            RLtools: N_ENVIRONMENTS 4, ON_POLICY_RUNNER_STEPS_PER_ENV 1024
#   steps 307200 = 75 x 4 x 1024          RLtools: 75 loop steps (iterations) of 4096 env steps
#   num_minibatches 16 (4096 / 256)       RLtools: BATCH_SIZE 256
#   update_epochs 2                       RLtools: N_EPOCHS 2
#   gamma 0.9, gae_lambda 0.95            RLtools: GAMMA 0.9, LAMBDA 0.95
#   clip_coef 0.2                         RLtools: EPSILON_CLIP 0.2
#   ent_coef 0                            RLtools: ACTION_ENTROPY_COEFFICIENT 0
#   init_log_std 0.693147 = ln 2          RLtools: INITIAL_ACTION_STD 2.0 (learned, state-independent)
#   norm_obs true                         RLtools: NORMALIZE_OBSERVATIONS true
#   norm_adv true                         RLtools: NORMALIZE_ADVANTAGE true (its default)
#   hidden_sizes 64,64, relu              RLtools: ACTOR/CRITIC_HIDDEN_DIM 64, 3 layers, RELU
#   learning_rate 1e-3, anneal_lr false   RLtools: Adam, alpha 1e-3, constant
#   adam_eps 1e-7                         RLtools: Adam with TensorFlow's defaults (epsilon 1e-7), the
#                                         PPO loop's default and what the benchmark program
#                                         src/rl/environments/pendulum/ppo/cpu/training.cpp uses;
#                                         the pendulum PPO config next to it (cpu/config.h) takes
#                                         PyTorch's 1e-8 (tried: median -168.2 over seeds 1-40)
#   clip_vloss false                      RLtools: a plain squared-error value loss
#   max_grad_norm 0.5, norm_reward true   not among the issue's settings, and not RLtools' (it
#                                         clips no gradient and scales no reward): Spotter's
#                                         continuous-control PPO, as in every other configs/ppo
#                                         file (CleanRL's ppo_continuous_action): the global
#                                         gradient norm clipped to 0.5, and rewards divided by
#                                         the running std of the discounted return (clip 10).
#                                         The evaluation return is the env's own reward either
#                                         way. The sweep section below runs the 2 x 2 (numbers
#                                         in plugins/agents/ppo/README.md)
#   vf_coef 0.5                           RLtools steps the critic with the actor's Adam object
#                                         (rl/algorithms/ppo/operations_generic.h, train()), each
#                                         parameter with its own moments; with a per-element Adam
#                                         the coefficient matters only through the gradient
#                                         clip and eps
#   eval: one evaluation at the end, 1000 deterministic episodes (the benchmark's 1000 episodes);
#   the run's summary.json keeps its seconds apart (eval_seconds), and bench/pendulum_race.sh
#   reports the training time without them.
# Where Spotter's PPO still differs from RLtools', each tried as an agent option over seeds 1 to
# 40 (closed-form dynamics; medians of the final 1000-episode return; this file: -166.5, and
# -176.4 without the clip and the reward scaling; plugins/agents/ppo/README.md has the table) and
# kept at Spotter's default, as none helps:
#   observation statistics      Gymnasium's, updated at every step. RLtools fixes them after one
#                               warm-up rollout (rl/algorithms/ppo/loop/core/config.h:
#                               OBSERVATION_NORMALIZATION_WARMUP_STEPS 1, NORMALIZE_OBSERVATIONS_
#                               CONTINUOUSLY false): agent.norm_obs_stats=warmup -174.9,
#                               first_rollout -174.5
#   initialization              CleanRL's orthogonal. RLtools: nn/layers/dense KaimingUniform
#                               (legacy), torch.nn.Linear's U(+-1/sqrt(fan_in)): agent.init=uniform
#                               -170.5
#   Adam's bias corrections     torch's. RLtools' PPO train() steps actor and critic with one Adam
#                               whose age counts both (rl/algorithms/ppo/operations_generic.h,
#                               nn/optimizers/adam): agent.adam_bias_correction=rltools -167.3
#   advantage normalization     per minibatch, as RLtools (its BATCH_SIZE is the minibatch;
#                               population std + 1e-8 there, unbiased std here): nothing to change
#   actions                     in torque units: RLtools' pendulum scales a [-1, 1] action by
#                               max_torque 2, so its std 2.0 is 4 N m here (init_log_std ln 4:
#                               -170.4). Its reward also charges the unclamped action
#                               (rl/environments/pendulum/operations_generic.h), Gymnasium's the
#                               clipped torque: an env difference
#   truncation                  bootstrapped from the final observation; RLtools gives the
#                               truncated step advantage 0 (estimate_generalized_advantages):
#                               tried by hand, -168.2
# (These settings are those of src/rl/environments/pendulum/ppo/cpu/config.h. The benchmark
# program cpu/training.cpp, MEDIUM mode, in the version read (a6ff4384), sets the same sizes but
# does not override INITIAL_ACTION_STD or NORMALIZE_OBSERVATIONS, whose PPO defaults are 0.5 and
# off; issue 8 fixes std 2.0 and normalization on. Tried without the clip and the reward scaling
# (init_log_std 0, the 0.5 in torque units, and norm_obs false): -186.2 over seeds 1-40.)
description: PPO on pendulum with RLtools' benchmark settings (4 envs x 1024 steps, 75 iterations, minibatch 256, 2 epochs), with Spotter's gradient clip and reward scaling
env: pendulum
agent: ppo
steps: 307200
eval-every: 307200
eval-episodes: 1000
threads: 1
set:
  agent.num_envs: 4
  agent.num_steps: 1024
  agent.update_epochs: 2
  agent.num_minibatches: 16
  agent.learning_rate: 1e-3
  agent.anneal_lr: false
  agent.gamma: 0.9
  agent.gae_lambda: 0.95
  agent.clip_coef: 0.2
  agent.clip_vloss: false
  agent.ent_coef: 0
  agent.vf_coef: 0.5
  agent.max_grad_norm: 0.5
  agent.adam_eps: 1e-7
  agent.norm_adv: true
  agent.norm_obs: true
  agent.norm_reward: true
  agent.init_log_std: 0.6931471805599453
  agent.hidden_sizes: "64,64"
  agent.activation: relu
# The seed study of the two choices that are not the issue's: `spotter sweep
# configs/ppo/pendulum-race.yaml --jobs 2 --out sweeps/pendulum-race` runs the 2 x 2 of them for
# seeds 1 to 40 (160 runs), `spotter report sweeps/pendulum-race --out reports/pendulum-race`
# gives each setting's median final return with its interval. `spotter train` ignores this part.
sweep:
  seeds: 40
  grid:
    - agent.max_grad_norm: [0.5, 0]
      agent.norm_reward: [true, false]
