// The datasets of type T in a data object: itself, or the leaves of a composite dataset.
// Private to the Representations module; not wrapped.
#ifndef vtkBEDataLeaves_h
#define vtkBEDataLeaves_h

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObject.h"
#include "vtkSmartPointer.h"

#include <vector>

template <typename T>
std::vector<T*> vtkBEDataLeaves(vtkDataObject* data)
{
  std::vector<T*> leaves;
  if (auto* one = T::SafeDownCast(data))
  {
    leaves.push_back(one);
  }
  else if (auto* cds = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cds->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* leaf = T::SafeDownCast(it->GetCurrentDataObject()))
      {
        leaves.push_back(leaf);
      }
    }
  }
  return leaves;
}

#endif
