# The five services, one subdirectory each, plus their shared shell (config, logging, signals, sd_notify).
