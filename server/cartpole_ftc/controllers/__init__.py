"""Control laws for the cart–pole: the chapter's finite-time law and a linear baseline."""
