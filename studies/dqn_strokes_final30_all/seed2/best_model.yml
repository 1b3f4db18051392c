final_error_m: 0.23694659003025528
timesteps: 20000
