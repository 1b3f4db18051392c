final_error_m: 0.06624470596603096
timesteps: 140000
