// Replaced by the graph model (issue 4).
