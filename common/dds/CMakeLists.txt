# DDS adaptor target (wsr_dds): conversions between core types and the IDL types.
