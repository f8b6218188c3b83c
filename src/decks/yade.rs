//! YADE deck (not implemented yet): the cross-check issue's YADE part.
