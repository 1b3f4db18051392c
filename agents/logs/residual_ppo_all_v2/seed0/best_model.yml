final_error_m: 0.06174239759671157
timesteps: 0
