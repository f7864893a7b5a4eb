// Hands a reader's full image to the pipeline: all of it, or (distributed runs) only the
// requested update extent. Not wrapped.
#ifndef vtkBEImagePiece_h
#define vtkBEImagePiece_h

#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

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
}

#endif
