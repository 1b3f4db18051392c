final_error_m: 0.11668028313208326
timesteps: 16384
