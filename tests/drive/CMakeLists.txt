# Tests labelled 'drive'.
