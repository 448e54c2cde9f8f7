#pragma once
// One attribute of a DCMTK data set read as a plain value, with what an
// absent or malformed one reads as: what the scanner (io/DicomScan.h) and
// the inbox's checks of a received object (inbox/ReceivedObject.h) share.

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcitem.h>

#include <string>

namespace volfocus::io {

// Every value, separated by backslashes as stored; empty when absent.
std::string dicomString(DcmItem& item, const DcmTagKey& tag);

// IS, SL, SS, UL or US (0028,0010 Rows is US, 0028,0008 Number of Frames
// IS); `fallback` when absent or not a number.
int dicomInteger(DcmItem& item, const DcmTagKey& tag, int fallback);

// Value `position` of a DS or FD attribute; false when there is none.
bool dicomNumber(DcmItem& item, const DcmTagKey& tag, double& value, unsigned long position = 0);

}  // namespace volfocus::io
