# Tests labelled 'core'.
