final_error_m: 0.032265612918842945
timesteps: 12288
