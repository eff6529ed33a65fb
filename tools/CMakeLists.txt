# User-facing programs live here; each subfolder has one job.
