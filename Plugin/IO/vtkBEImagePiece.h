// Hands a reader's full image to the pipeline: all of it, or (distributed runs) only the
// requested update extent. When the request asks for ghost levels (the executive then widens the
// piece's extent by that many voxels), the voxels outside the piece proper are marked in the
// standard vtkGhostType arrays, so filters downstream (HARDI Model passes them on) and
// ParaView's own (Contour, Slice, IceT) treat them as ghosts. Not wrapped.
#ifndef vtkBEImagePiece_h
#define vtkBEImagePiece_h

#include "vtkExtentTranslator.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerRequestKey.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>

inline void vtkBEOutputImagePiece(vtkImageData* full, vtkInformation* outInfo, vtkImageData* output)
{
  int uext[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), uext);
  const int* wext = full->GetExtent();
  const bool whole = uext[0] <= wext[0] && uext[1] >= wext[1] && uext[2] <= wext[2] &&
    uext[3] >= wext[3] && uext[4] <= wext[4] && uext[5] >= wext[5];
  if (whole || uext[0] > uext[1] || uext[2] > uext[3] || uext[4] > uext[5])
  {
    output->ShallowCopy(full);
    return;
  }
  output->SetExtent(uext);
  output->SetSpacing(full->GetSpacing());
  output->SetOrigin(full->GetOrigin());
  output->SetDirectionMatrix(full->GetDirectionMatrix());
  output->GetFieldData()->ShallowCopy(full->GetFieldData());
  output->GetPointData()->CopyAllocate(full->GetPointData(), output->GetNumberOfPoints());
  output->GetPointData()->CopyStructuredData(full->GetPointData(), wext, uext);

  // With ghost levels requested, the executive has widened the piece's extent by that many
  // voxels (vtkExtentTranslator); the piece proper is the same split without ghosts.
  const int ghosts = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
    : 0;
  const int pieces = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  if (ghosts > 0 && pieces > 1)
  {
    int zero[6];
    int whole6[6];
    std::copy(wext, wext + 6, whole6);
    vtkNew<vtkExtentTranslator> et;
    vtkInformationIntegerRequestKey* splitKey = vtkExtentTranslator::UPDATE_SPLIT_MODE();
    const int split = outInfo->Has(splitKey) ? outInfo->Get(splitKey) : et->GetSplitMode();
    et->PieceToExtentThreadSafe(outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()),
      pieces, 0, whole6, zero, split, 0);
    for (int a = 0; a < 3; ++a) // never beyond what this piece holds
    {
      zero[2 * a] = std::max(zero[2 * a], uext[2 * a]);
      zero[2 * a + 1] = std::min(zero[2 * a + 1], uext[2 * a + 1]);
    }
    output->GenerateGhostArray(zero); // points and cells outside the piece proper
  }
}

#endif
