# A2C on inverted-pendulum with RL Zoo's published hyperparameters where it has an entry for the task
# (rl-baselines3-zoo hyperparams/a2c.yml); every other value is Stable-Baselines3's A2C default,
# written out so that the experiment says what it ran.
# The Zoo's a2c.yml has no InvertedPendulum entry: SB3's A2C defaults throughout, the Zoo's
# defaults n_envs 1 and normalize false, and the 1e6 steps of its MuJoCo entries.
description: A2C on inverted-pendulum with SB3's A2C defaults, no Zoo entry (1 env x 5 steps, 1e6 steps)
env: inverted-pendulum
agent: a2c
steps: 1000000
eval-every: 20000      # Spotter's (the Zoo evaluates every 25000 steps with 5 episodes)
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 1              # Zoo default n_envs 1 (the entry sets none)
  agent.n_steps: 5               # SB3 A2C default n_steps 5
  agent.learning_rate: 7e-4      # SB3 A2C default learning_rate 7e-4, constant
  agent.lr_schedule: constant
  agent.gamma: 0.99              # SB3 A2C default
  agent.gae_lambda: 1.0          # SB3 A2C default: n-step returns
  agent.ent_coef: 0.0            # SB3 A2C default
  agent.vf_coef: 0.5             # SB3 A2C default
  agent.max_grad_norm: 0.5       # SB3 A2C default
  agent.normalize_advantage: false  # SB3 A2C default
  agent.use_rms_prop: true       # SB3 A2C default: RMSprop(alpha 0.99, eps rms_prop_eps)
  agent.rms_prop_alpha: 0.99     # SB3 A2C: alpha=0.99
  agent.rms_prop_eps: 1e-5       # SB3 A2C default rms_prop_eps 1e-5
  agent.norm_obs: false          # Zoo default normalize false
  agent.norm_reward: false       # Zoo default normalize false
  agent.clip_obs: 10             # VecNormalize default clip_obs 10
  agent.clip_reward: 10          # VecNormalize default clip_reward 10
  agent.hidden_sizes: "64,64"    # SB3 MlpPolicy default net_arch pi=[64, 64], vf=[64, 64]
  agent.activation: tanh         # SB3 MlpPolicy default activation_fn Tanh
  agent.init: orthogonal         # SB3 default ortho_init True
  agent.init_log_std: 0.0        # SB3 default log_std_init 0.0
