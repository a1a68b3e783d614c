# Benchmarks print figures; they never fail a build or a test on timing.
