"""The edges towards files: atomic writers (io), plots, the paper's figures and the report."""
