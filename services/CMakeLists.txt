# The five services, one subdirectory each.
