"""The paper's user study as a kit: make the clips, serve the rating page, analyse the answers."""
