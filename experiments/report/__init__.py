"""Reports from data: every committed result (``manifest``), rerun by ``run``, rendered into the
generated sections of the documents (``sections``, ``documents``)."""
