#include "core/DomeNeckRatio.h"

#include "core/Format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volfocus {

const char* toString(NeckClass neck) {
    switch (neck) {
    case NeckClass::Narrow: return "narrow neck";
    case NeckClass::Wide: return "wide neck";
    case NeckClass::Borderline: return "borderline neck";
    }
    return "";
}

Result<DomeNeckRatio> domeNeckRatio(double domeMm, double neckMm, double pointToleranceMm) {
    if (!std::isfinite(domeMm) || !std::isfinite(neckMm) || domeMm < 0.0 || neckMm < 0.0)
        return Error{format("A dome of {} mm and a neck of {} mm are not widths.", domeMm, neckMm)};
    if (!std::isfinite(pointToleranceMm) || pointToleranceMm < 0.0)
        return Error{format("A point tolerance of {} mm is not a distance.", pointToleranceMm)};
    const double widthTolerance = 2.0 * pointToleranceMm;
    if (neckMm <= widthTolerance) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "The neck's two points are %.2f mm apart, within the %.2f mm that placing them allows; "
                      "place them on either side of the neck.",
                      neckMm, widthTolerance);
        return Error{text};
    }
    DomeNeckRatio r;
    r.domeMm = domeMm;
    r.neckMm = neckMm;
    r.ratio = domeMm / neckMm;
    r.lowestRatio = std::max(0.0, domeMm - widthTolerance) / (neckMm + widthTolerance);
    r.highestRatio = (domeMm + widthTolerance) / (neckMm - widthTolerance);
    const bool surelyWide = neckMm - widthTolerance >= kWideNeckMm || r.highestRatio < kWideNeckRatio;
    const bool surelyNarrow = neckMm + widthTolerance < kWideNeckMm && r.lowestRatio >= kWideNeckRatio;
    r.neck = surelyWide ? NeckClass::Wide : surelyNarrow ? NeckClass::Narrow : NeckClass::Borderline;
    return r;
}

std::string domeNeckText(const DomeNeckRatio& r) {
    char text[96];
    std::snprintf(text, sizeof text, "dome/neck %.2f (%.2f-%.2f), %s", r.ratio, r.lowestRatio, r.highestRatio,
                  toString(r.neck));
    return text;
}

}  // namespace volfocus
