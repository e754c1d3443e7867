"""Controllers of the navigation loop: sliding-mode tracking (eqs. 16-22) and the final approach."""
