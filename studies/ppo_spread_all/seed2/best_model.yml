final_error_m: 0.6698812353973753
timesteps: 100000
