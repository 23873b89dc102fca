#include "ui/eliding_label.h"

// The class is defined in the header; this file gives AUTOMOC its moc.
