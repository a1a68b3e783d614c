# IDL → fastddsgen at build time (target wsr_idl).
