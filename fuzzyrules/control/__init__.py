"""Controllers of the navigation loop: sliding-mode tracking (eqs. 16-22) and the final approach.

They track a `reference.Reference` (the target's pose and motion) and stand on `robot` (kinematics) and
numpy; the simulator (`sim`) drives them.
"""
