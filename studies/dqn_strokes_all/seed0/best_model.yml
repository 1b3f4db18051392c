final_error_m: 0.06045356422564206
timesteps: 160000
