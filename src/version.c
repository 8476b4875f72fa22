#include "fss/fss.h"
#include "fss_version.h"

const char *fss_version(void) { return FSS_VERSION; }
const char *fss_git_revision(void) { return FSS_GIT_REV; }
