final_error_m: 0.05520727423414461
timesteps: 0
