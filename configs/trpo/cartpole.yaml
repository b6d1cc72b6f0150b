# TRPO on CartPole-v1 with RL Zoo's published hyperparameters (rl-baselines3-zoo
# hyperparams/trpo.yml, entry CartPole-v1, "Tuned": n_envs 2, n_timesteps 1e5, n_steps 512,
# batch_size 512, cg_damping 1e-3, gae_lambda 0.98, gamma 0.99, learning_rate 1e-3,
# n_critic_updates 20); every other value is sb3-contrib's TRPO default, written out so that
# the experiment says what it ran.
description: TRPO on cartpole with RL Zoo's settings (2 envs x 512 steps, cg_damping 1e-3, 20 critic epochs)
env: cartpole
agent: trpo
steps: 100000          # Zoo: n_timesteps 1e5
eval-every: 5000       # Spotter's, as configs/ppo/cartpole.yaml and configs/a2c/cartpole.yaml
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 2                  # Zoo: n_envs 2
  agent.n_steps: 512                 # Zoo: n_steps 512
  agent.batch_size: 512              # Zoo: batch_size 512
  agent.learning_rate: 1e-3          # Zoo: learning_rate 1e-3
  agent.gamma: 0.99                  # Zoo: gamma 0.99
  agent.gae_lambda: 0.98             # Zoo: gae_lambda 0.98
  agent.cg_max_steps: 15             # SB3 TRPO default cg_max_steps 15
  agent.cg_damping: 1e-3             # Zoo: cg_damping 1e-3
  agent.n_critic_updates: 20         # Zoo: n_critic_updates 20
  agent.line_search_shrinking_factor: 0.8 # SB3 TRPO default
  agent.line_search_max_iter: 10     # SB3 TRPO default
  agent.target_kl: 0.01              # SB3 TRPO default target_kl 0.01
  agent.normalize_advantage: true    # SB3 TRPO default
  agent.sub_sampling_factor: 1       # SB3 TRPO default
  agent.adam_eps: 1e-5               # SB3 ActorCriticPolicy: Adam eps 1e-5
  agent.norm_obs: false              # Zoo: no normalize for CartPole-v1
  agent.norm_reward: false           # Zoo: no normalize for CartPole-v1
  agent.clip_obs: 10                 # VecNormalize default clip_obs 10
  agent.clip_reward: 10              # VecNormalize default clip_reward 10
  agent.hidden_sizes: "64,64"        # SB3 MlpPolicy default net_arch pi=[64, 64], vf=[64, 64]
  agent.activation: tanh             # SB3 MlpPolicy default activation_fn Tanh
  agent.init: orthogonal             # SB3 default ortho_init True
  agent.init_log_std: 0.0            # SB3 default log_std_init 0.0
