"""Sub-commands of ``acromonk``; each module registers one command group."""
