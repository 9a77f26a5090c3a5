# Tests labelled 'radio'.
