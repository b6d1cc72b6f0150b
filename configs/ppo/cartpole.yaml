# PPO on CartPole-v1: CleanRL's ppo.py settings (benchmark/ppo.sh), which are also the agent's
# defaults, written out so that the experiment says what it ran.
description: PPO on cartpole with CleanRL's defaults (4 envs x 128 steps, 4 epochs x 4 minibatches)
env: cartpole
agent: ppo
steps: 100000
eval-every: 5000
eval-episodes: 10
threads: 1
set:
  agent.num_envs: 4
  agent.num_steps: 128
  agent.update_epochs: 4
  agent.num_minibatches: 4
  agent.learning_rate: 2.5e-4
  agent.anneal_lr: true
  agent.gamma: 0.99
  agent.gae_lambda: 0.95
  agent.clip_coef: 0.2
  agent.clip_vloss: true
  agent.ent_coef: 0.01
  agent.vf_coef: 0.5
  agent.max_grad_norm: 0.5
  agent.norm_adv: true
  agent.hidden_sizes: "64,64"
  agent.activation: tanh
