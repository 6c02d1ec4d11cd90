# One line per variant: its GPU kernels (variants/<name>/<name>.cu). The
# variant's header is registered in variants/variants.h.
octbench_add_variant(dda)
octbench_add_variant(reference)
octbench_add_variant(fullstack)
octbench_add_variant(parentstore)
octbench_add_variant(skipstore)
octbench_add_variant(stackless)
octbench_add_variant(stackless_thesis)
octbench_add_variant(wide)
octbench_add_variant(esvo)
octbench_add_variant(oracle)
octbench_add_variant(march)
