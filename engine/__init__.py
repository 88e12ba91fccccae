"""droplab's MPS engine: validated spec -> scene -> time loop -> result file (see DESIGN.md)."""
