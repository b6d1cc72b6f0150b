# A2C on CartPole-v1 with RL Zoo's published hyperparameters (rl-baselines3-zoo
# hyperparams/a2c.yml, entry CartPole-v1: n_envs 8, n_timesteps 5e5, policy MlpPolicy,
# ent_coef 0.0); every other value is Stable-Baselines3's A2C default, written out so that the
# experiment says what it ran.
description: A2C on cartpole with RL Zoo's settings (8 envs x 5 steps, RMSprop 7e-4, n-step returns)
env: cartpole
agent: a2c
steps: 500000          # Zoo: n_timesteps 5e5
eval-every: 5000       # Spotter's (the Zoo evaluates every 25000 steps with 5 episodes), as configs/ppo/cartpole.yaml
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 8              # Zoo: n_envs 8
  agent.n_steps: 5               # SB3 A2C default n_steps 5 (no Zoo entry)
  agent.learning_rate: 7e-4      # SB3 A2C default learning_rate 7e-4, constant
  agent.lr_schedule: constant
  agent.gamma: 0.99              # SB3 A2C default
  agent.gae_lambda: 1.0          # SB3 A2C default: n-step returns
  agent.ent_coef: 0.0            # Zoo: ent_coef 0.0
  agent.vf_coef: 0.5             # SB3 A2C default
  agent.max_grad_norm: 0.5       # SB3 A2C default
  agent.normalize_advantage: false  # SB3 A2C default
  agent.use_rms_prop: true       # SB3 A2C default: RMSprop(alpha 0.99, eps rms_prop_eps)
  agent.rms_prop_alpha: 0.99     # SB3 A2C: alpha=0.99
  agent.rms_prop_eps: 1e-5       # SB3 A2C default rms_prop_eps 1e-5
  agent.norm_obs: false          # Zoo: no normalize for CartPole-v1
  agent.norm_reward: false
  agent.hidden_sizes: "64,64"    # SB3 MlpPolicy default net_arch pi=[64, 64], vf=[64, 64]
  agent.activation: tanh         # SB3 MlpPolicy default activation_fn Tanh
  agent.init: orthogonal         # SB3 default ortho_init True
