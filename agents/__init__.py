"""Controllers for the F/A-18 env: the paper's NN1+NN2 CAS and baselines, behind one
Stable-Baselines3-style ``predict(observation, state, episode_start, deterministic)``."""
