final_error_m: 2.3734371151334046
timesteps: 250112
