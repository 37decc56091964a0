"""Where evaluations run: a local process pool (`local`) or Ray actors (`ray`); both give identical
results."""
