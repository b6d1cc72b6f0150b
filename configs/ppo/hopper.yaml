# PPO on Hopper-v5 (ODE port, plugins/envs/hopper).
# Every agent value is CleanRL's ppo_continuous_action.py default (vwxyzjn/cleanrl, the script its
# MuJoCo benchmark ran, docs/envs.md section 9): 1 env x 2048 steps, 10 epochs x 32
# minibatches (64 samples), Adam lr 3e-4 annealed linearly to 0, gamma 0.99, GAE lambda 0.95,
# clip 0.2 (value loss clipped too), entropy 0, value coefficient 0.5, gradient norm 0.5,
# advantages normalized per minibatch, no KL stop, separate 64-64 tanh actor and critic with a
# state-independent log-std starting at 0. CleanRL's wrappers NormalizeObservation (clip 10)
# and NormalizeReward(gamma) (clip 10) are the agent's norm_obs and norm_reward. ClipAction is
# the agent's own clipping of Box samples. backend eigen is Spotter's (same algorithm as torch).
# The zoo's Hopper-v4 settings (docs/envs.md section 9: 512-step rollouts, lr 9.8e-5, 256-256 ReLU,
# log-std -2) reached 2410 with one agent, inside the spread of CleanRL's 2382.86 +- 271.74 at 1M
# steps over 3 seeds (the reference here), so not clearly better: CleanRL's. Evaluation
# (deterministic, 10 episodes) every 20,000 steps is Spotter's, not CleanRL's: CleanRL reports its
# stochastic training episodes.
description: PPO on hopper with CleanRL's ppo_continuous_action.py settings (1 env x 2048 steps, 10 epochs x 32 minibatches)
env: hopper
agent: ppo
steps: 1000000
eval-every: 20000
eval-episodes: 10
threads: 1
set:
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
