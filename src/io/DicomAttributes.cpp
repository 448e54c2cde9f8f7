#include "io/DicomAttributes.h"

namespace volfocus::io {

std::string dicomString(DcmItem& item, const DcmTagKey& tag) {
    OFString value;
    if (item.findAndGetOFStringArray(tag, value).good()) return value.c_str();
    return {};
}

int dicomInteger(DcmItem& item, const DcmTagKey& tag, int fallback) {
    Sint32 s = 0;
    if (item.findAndGetSint32(tag, s).good()) return s;
    Uint16 u = 0;
    if (item.findAndGetUint16(tag, u).good()) return u;
    return fallback;
}

bool dicomNumber(DcmItem& item, const DcmTagKey& tag, double& value, unsigned long position) {
    Float64 v = 0.0;
    if (item.findAndGetFloat64(tag, v, position).bad()) return false;
    value = v;
    return true;
}

}  // namespace volfocus::io
