# TRPO on inverted-pendulum. The Zoo's trpo.yml has no InvertedPendulum entry: sb3-contrib's
# TRPO defaults throughout, the Zoo's defaults n_envs 1 and normalize false, and the 1e6 steps of
# its default entry (n_timesteps 1e6); written out so that the experiment says what it ran.
description: TRPO on inverted-pendulum with sb3-contrib's TRPO defaults, no Zoo entry (1 env x 2048 steps)
env: inverted-pendulum
agent: trpo
steps: 1000000         # Zoo default n_timesteps 1e6
eval-every: 20000      # Spotter's, as configs/a2c/inverted-pendulum.yaml
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 1                  # Zoo default n_envs 1
  agent.n_steps: 2048                # SB3 TRPO default n_steps 2048
  agent.batch_size: 128              # SB3 TRPO default batch_size 128
  agent.learning_rate: 1e-3          # SB3 TRPO default learning_rate 1e-3
  agent.gamma: 0.99                  # SB3 TRPO default gamma 0.99
  agent.gae_lambda: 0.95             # SB3 TRPO default gae_lambda 0.95
  agent.cg_max_steps: 15             # SB3 TRPO default cg_max_steps 15
  agent.cg_damping: 0.1              # SB3 TRPO default cg_damping 0.1
  agent.n_critic_updates: 10         # SB3 TRPO default n_critic_updates 10
  agent.line_search_shrinking_factor: 0.8 # SB3 TRPO default
  agent.line_search_max_iter: 10     # SB3 TRPO default
  agent.target_kl: 0.01              # SB3 TRPO default target_kl 0.01
  agent.normalize_advantage: true    # SB3 TRPO default
  agent.sub_sampling_factor: 1       # SB3 TRPO default
  agent.adam_eps: 1e-5               # SB3 ActorCriticPolicy: Adam eps 1e-5
  agent.norm_obs: false              # Zoo default normalize false
  agent.norm_reward: false           # Zoo default normalize false
  agent.clip_obs: 10                 # VecNormalize default clip_obs 10
  agent.clip_reward: 10              # VecNormalize default clip_reward 10
  agent.hidden_sizes: "64,64"        # SB3 MlpPolicy default net_arch pi=[64, 64], vf=[64, 64]
  agent.activation: tanh             # SB3 MlpPolicy default activation_fn Tanh
  agent.init: orthogonal             # SB3 default ortho_init True
  agent.init_log_std: 0.0            # SB3 default log_std_init 0.0
