"""The iteration's host code as Warp kernels over all worlds at once (eval=warp's device loop); the host code
in world/, control/ and tasks/ stays the reference, tests/evaluate/test_warp_kernels.py holds these to it."""
