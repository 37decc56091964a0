"""IPPO's parts (the command: experiment/ippo.py; docs/rl.md): agents (the predators of N worlds as one SB3
VecEnv), training (the budget in environment steps, the rows, the policy kept by validation), scoring (a
policy's team on the held-out lifetimes, summary.json's `test`), policy_file (the saved policy read back).
torch and SB3 are imported only where training or loading needs them (the `rl` extra).
"""
