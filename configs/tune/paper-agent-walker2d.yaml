# A tune of Walker2d's torso-pitch band under the paper's agent (tensorforce 0.6.5's PPO without a
# critic, docs/paper-agent.md): the search space, the rungs and the held-out seeds are
# configs/tune/walker2d.yaml's, so the two tunes differ only in the agent; the agent's settings
# are configs/paper-agent/walker2d.yaml's, each with its source beside it.
#   spotter tune configs/tune/paper-agent-walker2d.yaml --jobs 2 --out tunes/pa-walker2d
#
# Run on the project's AMD EPYC (quiet, --jobs 2): 69 runs in 16 min 29 s. No run reaches 3000;
# the pick, the +-0.5 band with -7, has a lower held-out AUC than no boundary: no verdict
# (docs/reproduction/tune-paper-agent-walker2d.md).
description: tune Walker2d's torso-pitch band (width, penalty, schedule) under the paper's agent
env: walker2d
agent: ppo
boundary: height-band
intervention: nudge,zero-velocity
steps: 1000000
eval-every: 10000
eval-episodes: 10
checkpoint-every: 100000
threads: 1
set:
  boundary.signal: torso_angle
  # The agent: tensorforce 0.6.5's PPO (Agent.create(agent='ppo', ...)) with its defaults, as
  # docs/paper-agent.md lists them; each value's source is a line of tensorforce's source at
  # tag 0.6.5 (paths inside tensorforce/). Values marked CHOICE are not tensorforce defaults.
  agent.num_envs: 1                      # parallel_interactions 1: agents/ppo.py:174
  agent.batch_episodes: 10               # CHOICE: batch_size has no default (agents/ppo.py:61-63,
                                         # 155); 10 as tensorforce's examples/quickstart.py:26-44
                                         # update every batch_size episodes, on the latest ones:
                                         # agents/ppo.py:161, 230; core/models/tensorforce.py:
                                         # 230-240, 1633-1650, 2127
  agent.num_steps: 10000                 # room for the batch: 10 episodes of at most 1000 steps
                                         # (memory 'minimum': core/models/tensorforce.py:518-522)
  agent.critic: false                    # baseline=None, the advantage is G_t: agents/ppo.py:166,
                                         # 241-249; core/models/tensorforce.py:1920-1926
  agent.gamma: 0.99                      # discount: agents/ppo.py:163
  agent.norm_adv: false                  # advantage_processing not passed: agents/ppo.py:241-249
  agent.norm_obs: false                  # no running statistics: agents/ppo.py:168
  agent.norm_reward: false               # reward_processing None: agents/ppo.py:163-164
  agent.obs_scaling: bounds              # state_preprocessing linear_normalization: agents/ppo.py:
                                         # 168; core/layers/normalization.py:69-89
                                         # (no observation bound is finite here: unchanged)
  agent.learning_rate: 1.0e-3            # agents/ppo.py:161
  agent.anneal_lr: false                 # a constant learning rate: agents/ppo.py:232-235
  agent.adam_eps: 1.0e-7                 # keras Adam's defaults: core/optimizers/tf_optimizer.py:
                                         # 27, 132-134
  agent.max_grad_norm: 0                 # clipping_threshold None: core/optimizers/
                                         # tf_optimizer.py:76, 89-90
  agent.minibatch_sampling: replacement  # subsampling_step draws with tf.random.uniform:
                                         # core/optimizers/subsampling_step.py:58-94
  agent.update_epochs: 10                # multi_step 10 Adam steps per update: agents/ppo.py:161;
                                         # core/optimizers/multi_step.py:56-60
  agent.minibatch_fraction: 0.33         # subsampling_fraction 0.33: agents/ppo.py:161
  agent.clip_range: tensorforce          # [1 / (1 + eps), 1 + eps]: core/objectives/
                                         # policy_gradient.py:133-145
  agent.clip_coef: 0.25                  # likelihood_ratio_clipping 0.25: agents/ppo.py:163
  agent.ent_coef: 0.01                   # CHOICE: entropy_regularization is 0 by default
                                         # (agents/ppo.py:172); the paper names entropy
                                         # regularization but not its value: 0.01.
                                         # tensorforce: -c mean(H) over the action's components,
                                         # core/models/tensorforce.py:2899-2922, core/policies/
                                         # stochastic_policy.py:221-233 (gaussian tensorforce
                                         # averages too)
  agent.hidden_sizes: "64,64"            # the 'auto' network, size 64, depth 2: core/networks/
                                         # auto.py:50
  agent.activation: tanh                 # Dense's default: core/layers/dense.py:48
  agent.init: orthogonal                 # orthogonal weights, zero biases: core/layers/dense.py:
                                         # 93-101; core/module.py:607-632
  agent.hidden_gain: 1                   # gain 1 (sqrt 2 only for relu): core/layers/dense.py:93-101
                                         # the heads' 0.01 is the plugin's as tensorforce's:
                                         # core/distributions/categorical.py:100-106,
                                         # core/distributions/gaussian.py:81-86
  agent.target_kl: 0                     # no early stop (tensorforce has none)
  agent.gaussian: tensorforce            # state-dependent spread, (softplus(z) + 0.2) / (log 2
                                         # + 0.2) x 0.25 for a bounded action, the sample
                                         # tanh-squashed into the bounds: core/distributions/
                                         # gaussian.py:44, 63-92, 154-183, 287-344
  agent.backend: eigen
  # Not used without a critic: gae_lambda, vf_coef, clip_vloss.
sweep:
  threshold: 3000
  grid:
    - boundary: none
    - boundary: height-band
      boundary.low: -0.25
      boundary.high: 0.25
      boundary.penalty: [0, -3, -7]
    - boundary: height-band
      boundary.low: -0.5
      boundary.high: 0.5
      boundary.penalty: [0, -3, -7]
    # The tight band with -7 taken off (widened past the 1 rad failure pitch) at 140,000 steps,
    # where it stopped leading in the paper grid; or widened gradually by 300,000.
    - boundary: height-band
      boundary.penalty: -7
      schedule.boundary.low: 'step:-0.25@0,-1.5@140000'
      schedule.boundary.high: 'step:0.25@0,1.5@140000'
    - boundary: height-band
      boundary.penalty: -7
      schedule.boundary.low: '-0.25@0,-1.5@300000'
      schedule.boundary.high: '0.25@0,1.5@300000'
tune:
  objective: auc
  threshold: 3000
  search_seeds: 3
  heldout_seeds: 101..110
  finalists: 2
  rungs:
    - {steps: 250000, seeds: 2, keep: 1/3}
    - {steps: 500000, seeds: 3, keep: 2}
    - {steps: 1000000, seeds: 3}
