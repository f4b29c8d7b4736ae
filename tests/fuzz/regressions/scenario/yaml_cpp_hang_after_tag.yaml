# Tocess_noise_std_deg: 0.01501,
     !easuremen10, mežsurement_cse}
