# TRPO on walker2d with RL Zoo's published hyperparameters (rl-baselines3-zoo hyperparams/trpo.yml,
# entry Walker2d-v4: <<: *mujoco-defaults, i.e. the pybullet-defaults: normalize true, n_envs 2,
# batch_size 128, n_steps 1024, gamma 0.99, gae_lambda 0.95, sub_sampling_factor 1,
# cg_max_steps 25, cg_damping 0.1, n_critic_updates 20, learning_rate 1e-3, and n_timesteps 1e6);
# every other value is sb3-contrib's TRPO default, written out so that the experiment says what
# it ran.
description: TRPO on walker2d with RL Zoo's settings (2 envs x 1024 steps, VecNormalize, 1e6 steps)
env: walker2d
agent: trpo
steps: 1000000         # Zoo: n_timesteps 1e6
eval-every: 20000      # Spotter's, as configs/a2c/walker2d.yaml
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 2                  # Zoo: n_envs 2
  agent.n_steps: 1024                # Zoo: n_steps 1024
  agent.batch_size: 128              # Zoo: batch_size 128
  agent.learning_rate: 1e-3          # Zoo: learning_rate 1e-3
  agent.gamma: 0.99                  # Zoo: gamma 0.99
  agent.gae_lambda: 0.95             # Zoo: gae_lambda 0.95
  agent.cg_max_steps: 25             # Zoo: cg_max_steps 25
  agent.cg_damping: 0.1              # Zoo: cg_damping 0.1
  agent.n_critic_updates: 20         # Zoo: n_critic_updates 20
  agent.line_search_shrinking_factor: 0.8 # SB3 TRPO default
  agent.line_search_max_iter: 10     # SB3 TRPO default
  agent.target_kl: 0.01              # SB3 TRPO default target_kl 0.01 (the Zoo sets 0.04 for HalfCheetah only)
  agent.normalize_advantage: true    # SB3 TRPO default
  agent.sub_sampling_factor: 1       # Zoo: sub_sampling_factor 1
  agent.adam_eps: 1e-5               # SB3 ActorCriticPolicy: Adam eps 1e-5
  agent.norm_obs: true               # Zoo: normalize true (VecNormalize, observations and rewards)
  agent.norm_reward: true            # Zoo: normalize true (VecNormalize, observations and rewards)
  agent.clip_obs: 10                 # VecNormalize default clip_obs 10
  agent.clip_reward: 10              # VecNormalize default clip_reward 10
  agent.hidden_sizes: "64,64"        # SB3 MlpPolicy default net_arch pi=[64, 64], vf=[64, 64]
  agent.activation: tanh             # SB3 MlpPolicy default activation_fn Tanh
  agent.init: orthogonal             # SB3 default ortho_init True
  agent.init_log_std: 0.0            # SB3 default log_std_init 0.0
