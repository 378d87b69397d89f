/* Short texts for the HD_E... codes. */
#include "hydrode/hd_error.h"

const char *hd_error_string(int code) {
  switch (code) {
  case HD_OK: return "success";
  case HD_EINVAL: return "invalid argument";
  case HD_ENOMEM: return "out of memory";
  case HD_EIO: return "input/output error";
  case HD_ESCENE: return "invalid scene";
  case HD_ENUMERIC: return "numerical failure";
  case HD_ESTATE: return "not allowed in the current state";
  default: return "unknown error";
  }
}
